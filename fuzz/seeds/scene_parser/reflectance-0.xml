<?xml version="1.0" encoding="utf-8"?>
<!-- Hard case: reflectance 0 everywhere: every photon dies at its first hit (Russian roulette
     with survival 0) and no surface reflects anything, so the image is the light alone and
     all indirect light is exactly 0.
     Checked by tests/hard_cases.rs; renders in Mitsuba 3 too (tools/mitsuba_ref.py). -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="128"/>
    <default name="photons" value="200000"/>

    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="lookup_size" value="100"/>
        <float name="global_lookup_radius" value="0.25"/>
    </integrator>

    <sensor type="perspective">
        <string name="fov_axis" value="x"/>
        <float name="fov" value="39.3077"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="diffuse" id="black"><rgb name="reflectance" value="0"/></bsdf>

    <shape type="rectangle">
        <transform name="to_world"><scale x="0.25" y="0.2" z="1"/><rotate x="1" angle="90"/><translate y="0.99"/></transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="18.387, 13.9873, 6.75357"/></emitter>
    </shape>

    <!-- the box [-1, 1]³, open toward the camera (+z) -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><translate y="-1"/></transform>
        <ref id="black"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="1"/></transform>
        <ref id="black"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><translate z="-1"/></transform>
        <ref id="black"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1"/></transform>
        <ref id="black"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1"/></transform>
        <ref id="black"/>
    </shape>
</scene>

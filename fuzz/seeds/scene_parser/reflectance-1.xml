<?xml version="1.0" encoding="utf-8"?>
<!-- Hard case: reflectance 1 everywhere in a box open toward the camera: Russian roulette never
     ends a path (survival 1), light leaves only through the opening, and every photon
     must still terminate (escape, or the safety depth) with power that neither grows nor
     shrinks along its path.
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
    <bsdf type="diffuse" id="one"><rgb name="reflectance" value="1"/></bsdf>

    <shape type="rectangle">
        <transform name="to_world"><scale x="0.25" y="0.2" z="1"/><rotate x="1" angle="90"/><translate y="0.99"/></transform>
        <ref id="one"/>
        <emitter type="area"><rgb name="radiance" value="3, 3, 3"/></emitter>
    </shape>

    <!-- the box [-1, 1]³, open toward the camera (+z) -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><translate y="-1"/></transform>
        <ref id="one"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="1"/></transform>
        <ref id="one"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><translate z="-1"/></transform>
        <ref id="one"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1"/></transform>
        <ref id="one"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1"/></transform>
        <ref id="one"/>
    </shape>
</scene>

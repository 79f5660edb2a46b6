<?xml version="1.0" encoding="utf-8"?>
<!-- Hard case: a glass sphere of index 2.4 (diamond) seen through total internal reflection:
     past 24.6° inside it every ray reflects, so eye and photon paths bounce many times
     inside before they leave; Fresnel must give exactly 1 there and energy must not grow.
     Checked by tests/hard_cases.rs; renders in Mitsuba 3 too (tools/mitsuba_ref.py). -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="128"/>
    <default name="photons" value="200000"/>
    <default name="caustic" value="100000"/>

    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="lookup_size" value="100"/>
        <float name="global_lookup_radius" value="0.25"/>
        <integer name="caustic_photons" value="$caustic"/>
        <float name="caustic_lookup_radius" value="0.05"/>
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

    <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.725, 0.71, 0.68"/></bsdf>
    <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf>
    <bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf>
    <bsdf type="diffuse" id="lightbsdf"><rgb name="reflectance" value="0.78, 0.78, 0.78"/></bsdf>
    <bsdf type="dielectric" id="diamond"><float name="int_ior" value="2.4"/><float name="ext_ior" value="1.0"/></bsdf>

    <!-- area light facing -y -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.25" y="0.2" z="1"/><rotate x="1" angle="90"/><translate y="0.99"/></transform>
        <ref id="lightbsdf"/>
        <emitter type="area"><rgb name="radiance" value="18.387, 13.9873, 6.75357"/></emitter>
    </shape>

    <!-- the box [-1, 1]³, open toward the camera (+z) -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><translate y="-1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><translate z="-1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1"/></transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1"/></transform>
        <ref id="green"/>
    </shape>

    <shape type="sphere">
        <point name="center" x="0" y="-0.45" z="0.1"/>
        <float name="radius" value="0.55"/>
        <ref id="diamond"/>
    </shape>
</scene>

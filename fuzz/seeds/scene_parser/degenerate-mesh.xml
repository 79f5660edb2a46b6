<?xml version="1.0" encoding="utf-8"?>
<!-- Hard case: degenerate (zero-area) triangles in meshes: the floor (degenerate.obj) mixes
     four good triangles with a repeated-vertex, a collinear and an all-equal triangle, and
     the area light is the same mesh, so light sampling must give zero-area triangles no
     photons and no samples (a NaN normal or a 1/0 pdf would show).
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

    <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.725, 0.71, 0.68"/></bsdf>
    <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf>
    <bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf>
    <bsdf type="diffuse" id="lightbsdf"><rgb name="reflectance" value="0.78, 0.78, 0.78"/></bsdf>

    <shape type="obj">
        <string name="filename" value="degenerate.obj"/>
        <transform name="to_world"><translate y="-1"/></transform>
        <ref id="white"/>
    </shape>
    <!-- the same mesh, 0.25 × 0.2 and upside down, as the light -->
    <shape type="obj">
        <string name="filename" value="degenerate.obj"/>
        <transform name="to_world"><scale x="0.25" y="1" z="0.2"/><rotate x="1" angle="180"/><translate y="0.99"/></transform>
        <ref id="lightbsdf"/>
        <emitter type="area"><rgb name="radiance" value="18.387, 13.9873, 6.75357"/></emitter>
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
</scene>

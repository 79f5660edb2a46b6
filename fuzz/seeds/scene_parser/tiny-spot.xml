<?xml version="1.0" encoding="utf-8"?>
<!-- Hard case: a spot light of cutoff 0.01°: nearly every photon lands in one spot 0.0005 wide on
     the floor, so the kd-tree balances hundreds of thousands of almost identical photons and
     every gather there finds k photons at nearly zero distance. The spot's power must come
     out the same as the path tracer's, and building must not recurse without end.
     Checked by tests/hard_cases.rs; renders in Mitsuba 3 too (tools/mitsuba_ref.py). -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="128"/>
    <default name="photons" value="200000"/>
    <!-- tests/hard_cases.rs also renders it with cutoff 2° and intensity 2500 (the same
         power, I·θ² kept), which the path tracer can see -->
    <default name="cutoff" value="0.01"/>
    <default name="intensity" value="1e8"/>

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

    <emitter type="spot">
        <transform name="to_world"><lookat origin="0, 0.9, 0" target="0.1, -1, -0.2" up="0, 0, 1"/></transform>
        <rgb name="intensity" value="$intensity"/>
        <float name="cutoff_angle" value="$cutoff"/>
    </emitter>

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
</scene>

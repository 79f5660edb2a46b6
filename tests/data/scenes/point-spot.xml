<?xml version="1.0" encoding="utf-8"?>
<!-- scenes/phong.xml with diffuse BSDFs in place of the Phong ones, so Mitsuba 3 can render it:
     checks the point and spot light conventions (units, spot falloff, to_world) against Mitsuba. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="128"/>
    <default name="photons" value="300000"/>

    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="lookup_size" value="120"/>
        <float name="global_lookup_radius" value="0.25"/>
    </integrator>

    <sensor type="perspective">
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
    <bsdf type="diffuse" id="glossy_blue"><rgb name="reflectance" value="0.1, 0.2, 0.5"/></bsdf>
    <bsdf type="diffuse" id="satin"><rgb name="reflectance" value="0.6, 0.5, 0.3"/></bsdf>

    <emitter type="point">
        <point name="position" x="0" y="0.8" z="0.3"/>
        <rgb name="intensity" value="2.5, 2.3, 2.0"/>
    </emitter>
    <!-- a spot from the upper right front onto the sphere -->
    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="0.8, 0.8, 1.5" target="-0.35, -0.6, -0.2" up="0, 1, 0"/>
        </transform>
        <rgb name="intensity" value="6, 5, 3"/>
        <float name="cutoff_angle" value="15"/>
    </emitter>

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
        <point name="center" x="-0.35" y="-0.6" z="-0.2"/>
        <float name="radius" value="0.4"/>
        <ref id="glossy_blue"/>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate y="1" angle="25"/>
            <translate x="0.45" y="-0.7" z="0.2"/>
        </transform>
        <ref id="satin"/>
    </shape>
</scene>

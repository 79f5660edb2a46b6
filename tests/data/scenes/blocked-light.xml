<?xml version="1.0" encoding="utf-8"?>
<!-- A light almost fully blocked: a point light inside a closed box (one-sided walls seen from
     inside are black backs, as in Mitsuba) whose bottom leaves a slit 0.01 wide; the few photons
     that leave through it land on the floor just below. About 1 in 1200 photon paths stores a photon, past
     the default emission cap of 500 paths per photon: the map must stop there, in bounded time,
     and say so. -->
<scene version="3.0.0">
    <default name="spp" value="4"/>
    <default name="res" value="32"/>

    <integrator type="photon_mapper">
        <integer name="global_photons" value="2000"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 6, 8" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <emitter type="point">
        <point name="position" x="0" y="1" z="0"/>
        <rgb name="intensity" value="10"/>
    </emitter>

    <bsdf type="diffuse" id="grey"/>

    <!-- The floor, outside the box. -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="10"/>
            <translate y="-0.01"/>
        </transform>
        <ref id="grey"/>
    </shape>

    <!-- The box: four walls and a lid, normals out. -->
    <shape type="rectangle">
        <transform name="to_world"><translate z="1"/><translate y="1"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="180"/><translate z="-1"/><translate y="1"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="1"/><translate y="1"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="-90"/><translate x="-1"/><translate y="1"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><translate y="2"/></transform>
        <ref id="grey"/>
    </shape>
    <!-- The box's bottom: 0.01 short of the wall at x = 1, so a slit opens onto the floor. -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <scale x="0.995" y="1" z="1"/>
            <translate x="-0.005"/>
        </transform>
        <ref id="grey"/>
    </shape>
</scene>

<?xml version="1.0" encoding="utf-8"?>
<!-- Door ajar, the gap hidden: door-ajar.xml's two rooms with the door open only 6 degrees,
     which leaves a slit about 1.4 cm wide between its free edge and the doorway (and a sliver
     above it), and the camera turned so that it sees the door's dark face and the room around
     it but not through the slit into the lit room. About one uniform photon path in a hundred
     reaches a surface the camera sees, one in a thousand within SPPM's radii: the scene where
     adaptive photon tracing pays most. The light is four times door-ajar's, so the camera's
     room is not black. Mitsuba 3 renders this file with its own path tracer in place of the
     integrator element. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="width" value="192"/>
    <default name="height" value="144"/>
    <default name="max_depth" value="-1"/>
    <default name="photons" value="400000"/>

    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <string name="fov_axis" value="x"/>
        <float name="fov" value="70"/>
        <transform name="to_world">
            <lookat origin="2.8, 1.3, 1.85" target="0, 0.8, -0.4" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <string name="pixel_format" value="rgb"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.7, 0.7, 0.7"/>
    </bsdf>
    <bsdf type="diffuse" id="tan">
        <rgb name="reflectance" value="0.55, 0.5, 0.45"/>
    </bsdf>
    <bsdf type="diffuse" id="wood">
        <rgb name="reflectance" value="0.55, 0.38, 0.22"/>
    </bsdf>

    <!-- The light: 0.7 x 0.7 under the left room's ceiling, facing down. -->
    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale x="0.35" y="0.35"/>
            <rotate x="1" angle="90"/>
            <translate x="-2" y="2.49" z="-0.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0, 0, 0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="1200, 1200, 1200"/>
        </emitter>
    </shape>

    <!-- Floor (y = 0, normal +y) and ceiling (y = 2.5, normal -y), each one rectangle through both rooms. -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale x="3" y="2"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="tan"/>
    </shape>
    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <scale x="3" y="2"/>
            <rotate x="1" angle="90"/>
            <translate y="2.5"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- The outer walls, facing in. -->
    <shape type="rectangle" id="wall-back">
        <transform name="to_world">
            <scale x="3" y="1.25"/>
            <translate y="1.25" z="-2"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="wall-front">
        <transform name="to_world">
            <scale x="3" y="1.25"/>
            <rotate y="1" angle="180"/>
            <translate y="1.25" z="2"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="wall-left">
        <transform name="to_world">
            <scale x="2" y="1.25"/>
            <rotate y="1" angle="90"/>
            <translate x="-3" y="1.25"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="wall-right">
        <transform name="to_world">
            <scale x="2" y="1.25"/>
            <rotate y="1" angle="-90"/>
            <translate x="3" y="1.25"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- The dividing wall (x in [-0.05, 0.05]) around the doorway: two pieces and a lintel. -->
    <shape type="cube" id="divider-back">
        <transform name="to_world">
            <scale x="0.05" y="1.25" z="1.2"/>
            <translate y="1.25" z="-0.8"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="cube" id="divider-front">
        <transform name="to_world">
            <scale x="0.05" y="1.25" z="0.4"/>
            <translate y="1.25" z="1.6"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="cube" id="lintel">
        <transform name="to_world">
            <scale x="0.05" y="0.25" z="0.4"/>
            <translate y="2.25" z="0.8"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- The door: 0.8 wide, 2.0 high, 0.04 thick, hinged at z = 0.4 and open 6 degrees into
         the lit room; its free edge leaves a slit of about 0.014 to the doorway's far side. -->
    <shape type="cube" id="door">
        <transform name="to_world">
            <scale x="0.02" y="1" z="0.4"/>
            <translate y="1" z="0.4"/>
            <rotate y="1" angle="-6"/>
            <translate z="0.4"/>
        </transform>
        <ref id="wood"/>
    </shape>
</scene>

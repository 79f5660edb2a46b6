<?xml version="1.0" encoding="utf-8"?>
<!-- Corner-problem scene: a closed room [-1,1]^3 (all six walls face inward),
     lit by a single point light. The camera sits inside and looks into the
     back-left corner where two walls and the floor meet; a cube sits on the
     floor near that corner, adding more concave contact edges. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="-1"/>
    <default name="photons" value="200000"/>

    <!-- photon's settings. With normal_exclusion false (on the command line: normal-exclusion off) the gather
         spheres reach across the corners: blue light bleeds onto the white walls and the cube's
         edges glow. That is the seed paper's corner problem.
         Mitsuba 3 renders this file with its own path tracer in place of this element
         (the reference script swaps it). -->
    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="lookup_size" value="200"/>
        <float name="global_lookup_radius" value="0.4"/>
        <boolean name="normal_exclusion" value="true"/>
        <float name="normal_threshold" value="0.9"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <string name="fov_axis" value="x"/>
        <float name="fov" value="60"/>
        <transform name="to_world">
            <lookat origin="0.7, 0.35, 0.85" target="-1, -0.55, -1" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <string name="pixel_format" value="rgb"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.75, 0.75, 0.75"/>
    </bsdf>
    <bsdf type="diffuse" id="blue">
        <rgb name="reflectance" value="0.15, 0.25, 0.65"/>
    </bsdf>
    <bsdf type="diffuse" id="orange">
        <rgb name="reflectance" value="0.7, 0.4, 0.1"/>
    </bsdf>

    <emitter type="point">
        <point name="position" x="0.4" y="0.75" z="0.3"/>
        <rgb name="intensity" value="1.5, 1.5, 1.5"/>
    </emitter>

    <!-- floor y=-1, normal +y -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- ceiling y=+1, normal -y -->
    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate x="0" y="1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- back wall z=-1, normal +z -->
    <shape type="rectangle" id="back">
        <transform name="to_world">
            <translate x="0" y="0" z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- front wall z=+1, normal -z (behind the camera) -->
    <shape type="rectangle" id="front">
        <transform name="to_world">
            <rotate y="1" angle="180"/>
            <translate x="0" y="0" z="1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- left wall x=-1, normal +x (blue) -->
    <shape type="rectangle" id="left">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1" y="0" z="0"/>
        </transform>
        <ref id="blue"/>
    </shape>
    <!-- right wall x=+1, normal -x -->
    <shape type="rectangle" id="right">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1" y="0" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- cube on the floor near the corner: side 0.5, 0.15 from the back wall -->
    <shape type="cube" id="block">
        <transform name="to_world">
            <scale value="0.25"/>
            <rotate y="1" angle="25"/>
            <translate x="-0.45" y="-0.75" z="-0.45"/>
        </transform>
        <ref id="orange"/>
    </shape>
</scene>

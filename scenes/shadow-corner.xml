<?xml version="1.0" encoding="utf-8"?>
<!-- Lit floor, shadowed wall: a spot shines straight down onto the floor in front of the back wall,
     its cone stopping just short of the wall, so the floor is brightly lit up to the edge and
     the wall above it gets only the light the floor sends back. The indirect light on either
     side of the edge differs by an order of magnitude.
     The room is scenes/corner.xml's closed box [-1,1]^3 (all six walls face inward). Written to
     show where each radiance-estimate remedy helps and where it hurts ("Choosing the radius" in
     the book); every photon setting is left at its default, so the scene renders the way a user
     who changes nothing sees it. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="-1"/>
    <default name="photons" value="400000"/>

    <!-- Only the photon count is stated: k, the radius and every remedy are the defaults.
         Mitsuba 3 renders this file with its own path tracer in place of this element. -->
    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <string name="fov_axis" value="x"/>
        <float name="fov" value="55"/>
        <transform name="to_world">
            <lookat origin="0.3, 0.2, 0.9" target="-0.3, -0.6, -1" up="0, 1, 0"/>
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

    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="-0.1, 0.95, -0.4" target="-0.1, -1, -0.4" up="0, 0, 1"/>
        </transform>
        <rgb name="intensity" value="10, 9.5, 8.5"/>
        <float name="cutoff_angle" value="19"/>
        <float name="beam_width" value="17"/>
    </emitter>
    <emitter type="point">
        <point name="position" x="0.6" y="0.8" z="0.7"/>
        <rgb name="intensity" value="0.2, 0.2, 0.2"/>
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

</scene>

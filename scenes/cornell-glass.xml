<?xml version="1.0" encoding="utf-8"?>
<!-- Cornell box with a glass sphere (dielectric, ior 1.5) and a mirror sphere (perfect conductor): caustics. Box spans [-1,1]^3, open at +z (camera side).
     rectangle / cube / sphere primitives; diffuse, dielectric and conductor BSDFs; one rgb area light. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="-1"/>
    <default name="photons" value="400000"/>
    <default name="caustic_photons" value="100000"/>

    <!-- photon's settings; Mitsuba 3 renders this file with its own path tracer in place of
         this element (tools/mitsuba_ref.py swaps it). -->
    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="caustic_photons" value="$caustic_photons"/>
        <integer name="lookup_size" value="120"/>
        <float name="global_lookup_radius" value="0.25"/>
        <float name="caustic_lookup_radius" value="0.05"/>
        <!-- No filter and no corner fix: measured against Mitsuba, each made this scene's
             error worse (book: "Choosing the radius"). -->
        <integer name="max_depth" value="$max_depth"/>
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
            <string name="pixel_format" value="rgb"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.725, 0.71, 0.68"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.63, 0.065, 0.05"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.14, 0.45, 0.091"/>
    </bsdf>
    <bsdf type="diffuse" id="lightbsdf">
        <rgb name="reflectance" value="0.78, 0.78, 0.78"/>
    </bsdf>

    <!-- area light: 0.5 x 0.4 rectangle just below the ceiling, facing -y -->
    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale x="0.25" y="0.2" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="0.99" z="0"/>
        </transform>
        <ref id="lightbsdf"/>
        <emitter type="area">
            <rgb name="radiance" value="18.387, 13.9873, 6.75357"/>
        </emitter>
    </shape>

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
    <!-- left wall x=-1, normal +x (red) -->
    <shape type="rectangle" id="left">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1" y="0" z="0"/>
        </transform>
        <ref id="red"/>
    </shape>
    <!-- right wall x=+1, normal -x (green) -->
    <shape type="rectangle" id="right">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1" y="0" z="0"/>
        </transform>
        <ref id="green"/>
    </shape>

    <bsdf type="dielectric" id="glass">
        <float name="int_ior" value="1.5"/>
        <float name="ext_ior" value="1.0"/>
    </bsdf>
    <bsdf type="conductor" id="mirror">
        <string name="material" value="none"/>
    </bsdf>

    <!-- glass sphere, radius 0.35, hovering 0.2 above the floor: the ball-lens
         focus (f = n r / (2 (n - 1)) = 0.525 from centre) lands near the floor -->
    <shape type="sphere" id="glass_sphere">
        <transform name="to_world">
            <scale value="0.35"/>
            <translate x="0.4" y="-0.45" z="0.3"/>
        </transform>
        <ref id="glass"/>
    </shape>
    <!-- mirror sphere, radius 0.4, resting on the floor at the back left -->
    <shape type="sphere" id="mirror_sphere">
        <transform name="to_world">
            <scale value="0.4"/>
            <translate x="-0.4" y="-0.6" z="-0.35"/>
        </transform>
        <ref id="mirror"/>
    </shape>
</scene>

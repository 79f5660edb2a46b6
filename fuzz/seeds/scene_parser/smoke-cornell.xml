<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box filled with thin haze: scenes/cornell-box.xml with a homogeneous medium
     (mean free path 4, twice the box's width: optical depth 0.5 across it, albedo 0.85, forward-scattering Henyey-Greenstein g = 0.4) inside a null-BSDF cube
     just inside the walls. The camera sits outside, in clear air; its rays enter the haze
     through the open front. The light sits in the haze, so its shape's exterior is the haze
     (where its photons start). -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="-1"/>
    <default name="photons" value="400000"/>

    <!-- photon's settings. Diffuse only: no caustic map is built; the haze gets a volume map.
         Mitsuba 3 renders this file with its own path tracer in place of this element
         (the reference script swaps it). -->
    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="lookup_size" value="120"/>
        <float name="global_lookup_radius" value="0.25"/>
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

    <medium type="homogeneous" id="haze">
        <float name="sigma_t" value="0.25"/>
        <rgb name="albedo" value="0.85, 0.85, 0.85"/>
        <phase type="hg">
            <float name="g" value="0.4"/>
        </phase>
    </medium>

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
        <ref name="exterior" id="haze"/>
        <emitter type="area">
            <rgb name="radiance" value="18.387, 13.9873, 6.75357"/>
        </emitter>
    </shape>

    <!-- the haze: a cube 0.995 of the box, so its faces never coincide with the walls -->
    <shape type="cube" id="haze_boundary">
        <transform name="to_world">
            <scale value="0.995"/>
        </transform>
        <bsdf type="null"/>
        <ref name="interior" id="haze"/>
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

    <!-- tall box -->
    <shape type="cube" id="tallbox">
        <transform name="to_world">
            <scale x="0.3" y="0.6" z="0.3"/>
            <rotate y="1" angle="18"/>
            <translate x="-0.35" y="-0.4" z="-0.35"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- short box -->
    <shape type="cube" id="shortbox">
        <transform name="to_world">
            <scale x="0.3" y="0.3" z="0.3"/>
            <rotate y="1" angle="-17"/>
            <translate x="0.35" y="-0.7" z="0.3"/>
        </transform>
        <ref id="white"/>
    </shape>
</scene>

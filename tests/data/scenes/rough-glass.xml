<?xml version="1.0" encoding="utf-8"?>
<!-- Rough glass of our own under the test sky: a GGX sphere (α 0.2, η 1.5) and a Beckmann
     cube (α 0.1, Mitsuba's default BK7), a smooth copper mirror, a checkerboard floor. The cube
     stands clear of the floor (coplanar faces would be a different test). Renders unchanged
     in Mitsuba 3. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="96"/>

    <integrator type="path">
        <integer name="max_depth" value="-1"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 1.5, 4.2" target="0, 0.5, 0" up="0, 1, 0"/>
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

    <emitter type="envmap">
        <string name="filename" value="assets/sky.exr"/>
        <transform name="to_world">
            <rotate y="1" angle="-40"/>
        </transform>
    </emitter>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="3"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.6"/>
                <rgb name="color1" value="0.1"/>
                <transform name="to_uv">
                    <scale x="6" y="6"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" x="-0.6" y="0.55" z="0"/>
        <float name="radius" value="0.55"/>
        <bsdf type="roughdielectric">
            <float name="int_ior" value="1.5"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>

    <shape type="cube">
        <transform name="to_world">
            <scale value="0.35"/>
            <rotate y="1" angle="30"/>
            <translate x="0.75" y="0.4" z="0.3"/>
        </transform>
        <bsdf type="roughdielectric">
            <float name="alpha" value="0.1"/>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.8" y="0.5"/>
            <translate x="0.2" y="0.9" z="-1.2"/>
        </transform>
        <bsdf type="conductor">
            <string name="material" value="Cu"/>
        </bsdf>
    </shape>
</scene>

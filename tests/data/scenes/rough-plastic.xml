<?xml version="1.0" encoding="utf-8"?>
<!-- env-plastic.xml with rough coats: a PLY mesh in red roughplastic (Beckmann, α 0.2) and
     a grey roughplastic cube (GGX, α 0.1, nonlinear), under the test sky on the textured floor.
     Renders unchanged in Mitsuba 3. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="96"/>

    <integrator type="path">
        <integer name="max_depth" value="-1"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 4.2" target="0, 0.6, 0" up="0, 1, 0"/>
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
        <float name="scale" value="0.8"/>
        <transform name="to_world">
            <rotate y="1" angle="30"/>
        </transform>
    </emitter>

    <texture type="checkerboard" id="checks">
        <rgb name="color0" value="0.7, 0.7, 0.65"/>
        <rgb name="color1" value="0.15, 0.2, 0.3"/>
        <transform name="to_uv">
            <scale x="4" y="2"/>
        </transform>
    </texture>

    <bsdf type="diffuse" id="floor">
        <texture type="bitmap" name="reflectance">
            <string name="filename" value="assets/tiles.png"/>
            <transform name="to_uv">
                <scale x="3" y="3"/>
            </transform>
        </texture>
    </bsdf>

    <bsdf type="diffuse" id="wall">
        <ref name="reflectance" id="checks"/>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="3"/>
        </transform>
        <ref id="floor"/>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale x="3" y="1.5"/>
            <translate y="1.5" z="-2"/>
        </transform>
        <ref id="wall"/>
    </shape>

    <shape type="ply">
        <string name="filename" value="assets/blob.ply"/>
        <transform name="to_world">
            <scale value="0.6"/>
            <translate x="-0.5" y="0.6" z="0"/>
        </transform>
        <bsdf type="roughplastic">
            <rgb name="diffuse_reflectance" value="0.8, 0.15, 0.1"/>
            <float name="int_ior" value="1.5"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>

    <shape type="cube">
        <transform name="to_world">
            <scale value="0.35"/>
            <rotate y="1" angle="25"/>
            <translate x="0.8" y="0.35" z="0.4"/>
        </transform>
        <bsdf type="roughplastic">
            <rgb name="diffuse_reflectance" value="0.5"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.1"/>
            <boolean name="nonlinear" value="true"/>
        </bsdf>
    </shape>
</scene>

<?xml version="1.0" encoding="utf-8"?>
<!-- A small box of our own with the textured and glossy things real Mitsuba files use, lit
     without an environment: a checkerboard floor by <ref>, a bitmap back wall, a plastic PLY
     mesh and a plastic cube, an area light whose radiance is a bitmap beside a plain one, and a spot light that
     projects a bitmap onto the left wall. Renders unchanged in Mitsuba 3. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="96"/>

    <integrator type="path">
        <integer name="max_depth" value="-1"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1, 4.6" target="0, 1, 0" up="0, 1, 0"/>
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

    <texture type="checkerboard" id="checks">
        <rgb name="color0" value="0.75"/>
        <rgb name="color1" value="0.1, 0.3, 0.15"/>
        <transform name="to_uv">
            <scale x="5" y="5"/>
        </transform>
    </texture>

    <bsdf type="diffuse" id="floor">
        <ref name="reflectance" id="checks"/>
    </bsdf>
    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.7"/>
    </bsdf>
    <bsdf type="diffuse" id="back">
        <texture type="bitmap" name="reflectance">
            <string name="filename" value="assets/tiles.png"/>
        </texture>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/></transform>
        <ref id="floor"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><translate y="1" z="-1"/></transform>
        <ref id="back"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1" y="1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1" y="1"/></transform>
        <ref id="white"/>
    </shape>

    <!-- The ceiling light: a bitmap's colours as radiance. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate x="1" angle="90"/>
            <translate y="1.99"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <texture type="bitmap" name="radiance">
                <string name="filename" value="assets/tiles.png"/>
            </texture>
        </emitter>
    </shape>

    <!-- A plain ceiling light beside it, for most of the light. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.2"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5" y="1.99" z="0.3"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <rgb name="radiance" value="12, 11, 9"/>
        </emitter>
    </shape>

    <emitter type="spot">
        <rgb name="intensity" value="8"/>
        <float name="cutoff_angle" value="25"/>
        <texture type="bitmap" name="texture">
            <string name="filename" value="assets/tiles.png"/>
        </texture>
        <transform name="to_world">
            <lookat origin="0.5, 1.2, 0.5" target="-1, 1.2, 0" up="0, 1, 0"/>
        </transform>
    </emitter>

    <shape type="ply">
        <string name="filename" value="assets/blob.ply"/>
        <transform name="to_world">
            <scale value="0.35"/>
            <translate x="-0.35" y="0.35" z="-0.2"/>
        </transform>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.2, 0.3, 0.8"/>
            <float name="int_ior" value="1.6"/>
        </bsdf>
    </shape>

    <shape type="cube">
        <transform name="to_world">
            <scale value="0.25"/>
            <rotate y="1" angle="-20"/>
            <translate x="0.45" y="0.25" z="0.3"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="plastic">
                <rgb name="diffuse_reflectance" value="0.8, 0.6, 0.2"/>
                <boolean name="nonlinear" value="true"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>

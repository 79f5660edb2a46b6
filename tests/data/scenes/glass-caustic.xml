<?xml version="1.0" encoding="utf-8"?>
<!-- A caustic and little else: a small area light high to the left shines through a glass
     sphere (ior 1.5), which focuses it into a bright spot on the floor beside its shadow. A
     diffuse floor and back wall take the indirect light. The light is an area light, not a
     spot, so that Mitsuba's path tracer finds the caustic (a sampled direction from the floor
     can refract through the sphere and hit the light) and the reference is independent. Used
     by the book's "Choosing the radius" to measure SPPM's radius schedules on a caustic.
     Renders unchanged in Mitsuba 3. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="128"/>
    <default name="max_depth" value="-1"/>
    <default name="photons" value="100000"/>

    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="caustic_photons" value="$photons"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 3.4" target="0.2, 0.2, 0" up="0, 1, 0"/>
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
        <rgb name="reflectance" value="0.7, 0.7, 0.7"/>
    </bsdf>

    <!-- the light: a 0.4 x 0.4 square low to the left and behind, facing the sphere, so the
         caustic lands on the floor clear of the sphere, between it and the camera -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.2"/>
            <lookat origin="-2.0, 1.6, -0.6" target="-0.2, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="40, 40, 40"/>
        </emitter>
    </shape>

    <shape type="sphere">
        <point name="center" x="-0.2" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>

    <!-- floor y = 0 -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="2.5"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- back wall z = -1.5 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="2.5"/>
            <translate x="0" y="2.5" z="-1.5"/>
        </transform>
        <ref id="white"/>
    </shape>
</scene>

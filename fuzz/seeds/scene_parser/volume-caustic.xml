<?xml version="1.0" encoding="utf-8"?>
<!-- A volumetric caustic: a spot light shines down into haze and through a glass sphere,
     which focuses it into a bright cone below (the volume caustic) and a caustic on the floor.
     The haze (mean free path 3.3, albedo 0.9, isotropic) fills a null-BSDF box just inside the
     floor and the back wall; the camera looks in from the clear air in front, and the spot
     hangs in the clear air above (nothing in the haze comes closer to it than 0.5, which keeps
     a path tracer's 1/d² shadow-ray fireflies down). The sphere's outside is the haze, and says
     so: light leaving the glass enters it.
     A path tracer, Mitsuba's included, cannot find the caustics: a delta light seen through a
     delta (glass) surface is never hit by a sampled direction nor joined by a shadow ray. Its
     references show the haze and floor lit directly and by multiple scattering, and the
     sphere's shadow; the caustics are the photon maps' alone. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="-1"/>
    <default name="photons" value="200000"/>

    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="caustic_photons" value="400000"/>
        <integer name="lookup_size" value="120"/>
        <float name="global_lookup_radius" value="0.25"/>
        <float name="volume_lookup_radius" value="0.1"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <string name="fov_axis" value="x"/>
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0.3, 4.6" target="0, -0.1, 0" up="0, 1, 0"/>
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
        <float name="sigma_t" value="0.3"/>
        <rgb name="albedo" value="0.9, 0.9, 0.9"/>
        <phase type="isotropic"/>
    </medium>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.7, 0.7, 0.7"/>
    </bsdf>

    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="0, 2.0, 0" target="0, -1, 0" up="0, 0, 1"/>
        </transform>
        <rgb name="intensity" value="60, 60, 60"/>
        <float name="cutoff_angle" value="14"/>
        <float name="beam_width" value="11"/>
    </emitter>

    <!-- the haze: x in [-1.2, 1.2], y in [-0.995, 1.505], z in [-1.2, 1.2] -->
    <shape type="cube" id="haze_boundary">
        <transform name="to_world">
            <scale x="1.2" y="1.25" z="1.2"/>
            <translate x="0" y="0.255" z="0"/>
        </transform>
        <bsdf type="null"/>
        <ref name="interior" id="haze"/>
    </shape>

    <shape type="sphere" id="glass">
        <point name="center" x="0" y="0.2" z="0"/>
        <float name="radius" value="0.35"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
        <ref name="exterior" id="haze"/>
    </shape>

    <!-- floor y=-1, normal +y -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="2"/>
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- back wall z=-1.25, normal +z -->
    <shape type="rectangle" id="back">
        <transform name="to_world">
            <scale value="2"/>
            <translate x="0" y="1" z="-1.25"/>
        </transform>
        <ref id="white"/>
    </shape>
</scene>

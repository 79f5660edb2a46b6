<?xml version="1.0" encoding="utf-8"?>
<!-- Hard case: a point light inside a closed box (all six walls, albedo 0.5): no photon escapes,
     so every path ends by Russian roulette and the power stored in the global map must be
     Φ / (1 − ρ) = 2Φ (each diffuse hit stores, and the expected number of hits is Σ ρᵏ).
     Checked by tests/hard_cases.rs; renders in Mitsuba 3 too (tools/mitsuba_ref.py). -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="128"/>
    <default name="photons" value="200000"/>

    <integrator type="photon_mapper">
        <integer name="global_photons" value="$photons"/>
        <integer name="lookup_size" value="100"/>
        <float name="global_lookup_radius" value="0.25"/>
    </integrator>

    <sensor type="perspective">
        <string name="fov_axis" value="x"/>
        <float name="fov" value="90"/>
        <transform name="to_world">
            <lookat origin="0, 0, 0.9" target="0, 0, 0" up="0, 1, 0"/>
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
    <bsdf type="diffuse" id="half"><rgb name="reflectance" value="0.5"/></bsdf>

    <emitter type="point">
        <point name="position" x="0.2" y="0.5" z="-0.3"/>
        <rgb name="intensity" value="1, 1, 1"/>
    </emitter>
    <!-- a closed cube, normals inward -->
    <shape type="cube">
        <boolean name="flip_normals" value="true"/>
        <ref id="half"/>
    </shape>
</scene>

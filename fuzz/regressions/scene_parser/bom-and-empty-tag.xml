 <>
        </transform>
        <rgb name="intensity" value="60, 60, 60"/>
        <float name="cutoff_angle" value="14"/>
        <float name="beam_width" value="11"/>
    </emitter>

    <!-- the haze: x in [-1.2, 1.2], y in [-0.995, 1.505], z in [-1.2, 1.2] -->
    <shape type="cube" id="haze_boundary">
        <transform name="to_world">
            <scale x="1.2" y="1.2
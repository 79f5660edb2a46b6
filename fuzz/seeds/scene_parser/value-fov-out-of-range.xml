<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="270"/>
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="16"/>
        </film>
    </sensor>
</scene>

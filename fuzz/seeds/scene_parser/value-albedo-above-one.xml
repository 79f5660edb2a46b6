<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="16"/>
        </film>
    </sensor>
    <medium type="homogeneous" id="m">
        <rgb name="albedo" value="1.5, 0.5, 0.5"/>
    </medium>
</scene>

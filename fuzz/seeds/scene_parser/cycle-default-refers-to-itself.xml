<scene version="3.0.0">
    <default name="size" value="2*$size"/>
    <sensor type="perspective">
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="16"/>
        </film>
    </sensor>
</scene>

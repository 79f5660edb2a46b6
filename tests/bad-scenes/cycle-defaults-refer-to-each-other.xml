<scene version="3.0.0">
    <default name="a" value="$b"/>
    <default name="b" value="$a"/>
    <sensor type="perspective">
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="16"/>
        </film>
    </sensor>
</scene>

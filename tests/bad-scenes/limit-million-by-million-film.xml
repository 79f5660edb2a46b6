<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm">
            <integer name="width" value="1000000"/>
            <integer name="height" value="1000000"/>
        </film>
    </sensor>
</scene>

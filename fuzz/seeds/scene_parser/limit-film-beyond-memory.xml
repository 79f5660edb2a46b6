<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm">
            <integer name="width" value="40000"/>
            <integer name="height" value="40000"/>
        </film>
    </sensor>
</scene>

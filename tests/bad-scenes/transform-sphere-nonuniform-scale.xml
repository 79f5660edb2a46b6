<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="16"/>
        </film>
    </sensor>
    <shape type="sphere">
        <transform name="to_world">
            <scale x="1" y="2" z="1"/>
        </transform>
    </shape>
</scene>

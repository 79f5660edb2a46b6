<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="16"/>
        </film>
    </sensor>
    <shape type="serialized">
        <string name="filename" value="meshes/serialized-truncated.serialized"/>
    </shape>
</scene>

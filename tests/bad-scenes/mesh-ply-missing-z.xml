<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="16"/>
        </film>
    </sensor>
    <shape type="ply">
        <string name="filename" value="meshes/ply-missing-z.ply"/>
    </shape>
</scene>

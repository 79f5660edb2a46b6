<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="16"/>
        </film>
    </sensor>
    <bsdf type="diffuse" id="floor"/>
    <shape type="rectangle" id="floor">
        <ref id="floor"/>
    </shape>
</scene>

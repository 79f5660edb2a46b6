<scene version="3.0.0">
    <!-- Five independent mistakes; one load must report all five, in this order. -->
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <film type="hdrfilm">
            <integer name="width" value="big"/>
        </film>
    </sensor>
    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.8"/>
        <float name="roughness" value="0.1"/>
    </bsdf>
    <shape type="sphere">
        <float name="radius" value="-1"/>
        <ref id="white"/>
    </shape>
    <shape type="teapot"/>
    <emitter type="laser"/>
    <shape type="rectangle">
        <ref id="white"/>
    </shape>
</scene>

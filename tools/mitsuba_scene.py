"""Shared by the Mitsuba tools: pick the fastest variant, and load a photon scene file in
Mitsuba 3 with its own <integrator> (e.g. photon_mapper) removed, so Mitsuba's is used."""
import os, re, tempfile
import mitsuba as mi


def set_variant():
    """llvm_ad_rgb when Debian's libllvm19 is there, else scalar_rgb (or MI_VARIANT: the LLVM
    variant fails to compile some scenes' kernels, e.g. with envmaps); returns the name."""
    if os.environ.get('MI_VARIANT'):
        mi.set_variant(os.environ['MI_VARIANT']); return os.environ['MI_VARIANT']
    try:
        mi.set_variant('llvm_ad_rgb'); return 'llvm_ad_rgb'
    except Exception:
        mi.set_variant('scalar_rgb'); return 'scalar_rgb'


def load_without_integrator(scene_fn, **defaults):
    """The scene, loaded beside its file (relative mesh paths resolve), minus its integrator;
    `defaults` override the file's <default> values (e.g. res=128)."""
    text = open(scene_fn).read()
    text, n = re.subn(r'<integrator\b[^>]*?/>', '', text, count=1)
    if not n:
        text = re.sub(r'<integrator\b.*?</integrator>', '', text, count=1, flags=re.S)
    with tempfile.NamedTemporaryFile('w', suffix='.xml', dir=os.path.dirname(os.path.abspath(scene_fn)),
                                     delete=False) as f:
        f.write(text); tmp = f.name
    try:
        return mi.load_file(tmp, **{k: str(v) for k, v in defaults.items()})
    finally:
        os.unlink(tmp)

"""Prints the table of Mitsuba 3's named conductor materials as its RGB variants see them
(`crates/photon-scene/src/conductors.rs`): for every `NAME.eta.spd`/`NAME.k.spd` pair in
Mitsuba's data, the RGB `eta` and `k` that `scalar_rgb` derives from the spectra (read back
from the loaded BSDF). The spectra are Mitsuba's data; what photon keeps is these numbers.

usage: python3 tools/conductor_iors.py > crates/photon-scene/src/conductors.rs  (pip install mitsuba)"""
import glob, os
import mitsuba as mi

mi.set_variant('scalar_rgb')
mi.set_log_level(mi.LogLevel.Error)  # its out-of-gamut clamping notes would mix into the table
folder = os.path.join(os.path.dirname(mi.__file__), 'data', 'ior')
names = sorted(os.path.basename(f)[:-8] for f in glob.glob(folder + '/*.eta.spd'))
rows = []
for n in names:
    try:
        p = mi.traverse(mi.load_dict({'type': 'conductor', 'material': n}))
    except Exception:
        continue
    e, k = list(p['eta.value']), list(p['k.value'])
    rows.append(f'    ("{n}", [{e[0]:.6}, {e[1]:.6}, {e[2]:.6}], [{k[0]:.6}, {k[1]:.6}, {k[2]:.6}]),')
print(f'''//! Mitsuba 3's named conductor materials (`material` of `conductor` and `roughconductor`): the
//! RGB `eta` and `k` its RGB variants derive from its measured spectra, made by
//! `tools/conductor_iors.py` (Mitsuba {mi.__version__}). Generated: do not edit.

/// `(name, eta, k)` per material, sorted by name.
pub const CONDUCTORS: &[(&str, [f32; 3], [f32; 3])] = &[
''' + '\n'.join(rows) + '\n];')

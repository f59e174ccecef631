"""One-off: the OC4 hull's WAMIT files by Capytaine (3 m panels, 30 frequencies 0.05–3 rad/s)."""
import glob
import os

import xarray as xr
from semisub.config import load_config
cfg = load_config("examples/floating_wind.toml", ["hydrodynamics.bem_panel_size=3.0", "hydrodynamics.bem_frequencies=[0.05, 3.0, 30]",
                                                  "hydrodynamics.bem_cache_dir='/tmp/oc4deck/cache'"])
from semisub.plant import Plant
Plant(cfg)  # the BEM solve (cached in /tmp/oc4deck/cache)
files = glob.glob("/tmp/oc4deck/cache/bem_*.nc")
print(files)
from capytaine.io.xarray import merge_complex_values
from capytaine.io.wamit import export_to_wamit
ds = merge_complex_values(xr.open_dataset(files[0]))
ds = ds.sel(wave_direction=0.0) if "wave_direction" in ds.dims and ds.wave_direction.size > 1 else ds
for name in ("added_mass", "radiation_damping"):  # their symmetric parts, as semisub's BEM source takes them
    ds[name] = 0.5 * (ds[name] + ds[name].rename(radiating_dof="influenced_dof", influenced_dof="radiating_dof"))
export_to_wamit(ds, "tests/data/oc4_openfast/HydroData/oc4semi", exports=("1", "3", "hst"))
print(os.listdir("tests/data/oc4_openfast/HydroData"))

"""The data layers (structures, quantities, core) must import without wgpu."""

from __future__ import annotations

import subprocess
import sys
import textwrap


def test_data_layers_do_not_import_wgpu():
    code = textwrap.dedent(
        """
        import sys
        import sciscope.core
        import sciscope.core.camera
        import sciscope.core.colormaps
        import sciscope.core.materials
        import sciscope.core.options
        import sciscope.core.palette
        import sciscope.core.registry
        import sciscope.core.scene
        import sciscope.core.validation
        import sciscope.quantities
        import sciscope.structures
        bad = sorted(m for m in sys.modules if m == "wgpu" or m.startswith("wgpu."))
        print("LOADED:" + ",".join(bad))
        """
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "LOADED:" in out.stdout
    loaded = out.stdout.split("LOADED:")[1].strip()
    assert loaded == "", f"importing the data layers pulled in: {loaded}"


def test_registering_structures_does_not_import_wgpu():
    code = textwrap.dedent(
        """
        import sys
        import numpy as np
        import sciscope as ps
        pc = ps.register_point_cloud("p", np.random.rand(10, 3))
        pc.add_scalar_quantity("s", np.arange(10.0), enabled=True)
        ps.register_surface_mesh("m", np.eye(3), [[0, 1, 2]])
        ps.get_view_as_json()
        print("WGPU:" + str("wgpu" in sys.modules))
        """
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "WGPU:False" in out.stdout

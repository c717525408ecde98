"""``import sciscope.implot``: imgui-bundle's implot module itself (see sciscope.imgui)."""

import sys

from imgui_bundle import implot as _implot

sys.modules[__name__] = _implot

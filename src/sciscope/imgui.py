"""``import sciscope.imgui as psim``: imgui-bundle's imgui module itself.

This module puts imgui-bundle's ``imgui`` in its own place in ``sys.modules``, so
``sciscope.imgui`` (imported or reached as an attribute) is that very module object and
every name of it is there. Importing ``sciscope`` alone does not load imgui-bundle.
"""

import sys

from imgui_bundle import imgui as _imgui

sys.modules[__name__] = _imgui

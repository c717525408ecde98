"""Scene data without any GPU code: registry, options, camera math, colormaps, materials."""

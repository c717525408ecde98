"""The wgpu engine: device, frame graph, renderers. The only layer that imports wgpu."""

"""Exports for other tools: glTF animation (`gltf`), plain keyframes (`keyframes`), ONNX policies (`policy`)."""

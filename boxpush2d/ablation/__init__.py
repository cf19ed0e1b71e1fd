"""Ablation studies: study files, runners (local, Ray), the results store, statistics and reports."""

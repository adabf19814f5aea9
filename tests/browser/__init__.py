"""Tests in a real browser (headless Chromium): the report, JupyterLab, the explorer."""

"""Our commands besides the driver: build-window-table and robustness-curve."""

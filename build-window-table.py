#! /usr/bin/env python3
"""Build a table of advantageous windows (Algorithm 1); see `./build-window-table.py --help`."""

from adversarial_translate.commands.build_window_table import main

if __name__ == "__main__":
    main()

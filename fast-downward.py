#! /usr/bin/env python3
"""Fast Downward with adversarial operator removal: run it exactly like FD's fast-downward.py."""

from adversarial_driver.main import main

if __name__ == "__main__":
    main()

from .translator import main

main()

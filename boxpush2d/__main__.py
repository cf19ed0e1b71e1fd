from boxpush2d.cli import main

main()

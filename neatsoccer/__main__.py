from neatsoccer.cli import main

raise SystemExit(main())

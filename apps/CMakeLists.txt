# apps: see docs/architecture.md

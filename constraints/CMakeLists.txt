# constraints: see docs/architecture.md

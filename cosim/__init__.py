"""Orchestration: scenarios, the co-simulation master, the zenoh bus, the CLI.

Kept import-light: `import cosim` pulls in neither zenoh nor DART.
"""

"""Robot plans from classical planners, run as separate processes through unified-planning."""

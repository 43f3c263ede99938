"""What leaves heavylift: configuration sheets (PDF, HTML, JSON, CSV) and flight-controller
parameters (PX4, with the matching ArduPilot frame)."""

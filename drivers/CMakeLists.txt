# Sensor drivers, written only against hal/ interfaces.

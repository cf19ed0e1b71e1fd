"""The physics world built from a SceneSpec, its contact ledger and ray sensors."""

from boxpush2d.physics.contacts import Contact, ContactLedger
from boxpush2d.physics.sensors import RaySensor, RaySensorConfig
from boxpush2d.physics.world import World

__all__ = ["Contact", "ContactLedger", "RaySensor", "RaySensorConfig", "World"]

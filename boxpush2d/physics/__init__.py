"""The physics world built from a SceneSpec, its contact ledger, ray sensors and their ray layout."""

from boxpush2d.physics.contacts import Contact, ContactLedger
from boxpush2d.physics.raylayout import RayLayout
from boxpush2d.physics.sensors import RaySensor, RaySensorConfig
from boxpush2d.physics.world import World

__all__ = ["Contact", "ContactLedger", "RayLayout", "RaySensor", "RaySensorConfig", "World"]

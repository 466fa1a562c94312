# The event-camera simulator (knows nothing of tracking or file formats).
evtrack_module(NAME sim DEPS evtrack::core)

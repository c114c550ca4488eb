world: {mode: lockstep
leader: [

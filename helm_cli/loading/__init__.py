"""Loading: PDDL text → `pddl` AST → our checked, immutable :class:`~helm_cli.loading.task.Task`."""

# No action set: learners choose among the single method of the `method` group.
name: none
methods: []

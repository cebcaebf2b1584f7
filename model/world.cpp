// placeholder: being written (world primitives)

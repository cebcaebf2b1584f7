# the renderer (issue 4): being written

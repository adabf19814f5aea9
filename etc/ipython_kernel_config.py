# Configuration of every IPython kernel in the study's environment (make env copies it
# to .venv/etc/ipython/, where IPython reads a venv's own configuration).
#
# A cell's stored outputs are what its Python code prints, shows and warns: nbval
# compares them with a fresh run. With fd-level capture on (ipykernel's default), whatever
# any thread or C library writes to the process's file descriptors lands in whichever
# cell runs at that moment: ipykernel's own "IOStream.flush timed out" when a loaded
# machine starves its I/O thread, or a library's console message. That made nbval fail
# at random on a cell whose outputs were otherwise identical. Python-level output,
# warnings included, is captured as before; process-level output goes to the console of
# the process that started the kernel (papermill's terminal, the Jupyter server's log).
c = get_config()  # noqa: F821
c.IPKernelApp.capture_fd_output = False

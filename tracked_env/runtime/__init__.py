"""What the package needs of its process: the numba cache stamp of its kernels and a
Ray cluster when a Ray backend is asked for."""

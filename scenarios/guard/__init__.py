"""What a scenario may do to the machine: whether the code it names may run (trust), the one
loader of that code (usercode), files read without blocking (readfile), outputs written by
rename, never through a link (safeio).
"""

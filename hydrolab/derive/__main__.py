"""``python -m hydrolab.derive``: regenerate the element kernels."""
from .codegen import write

if __name__ == "__main__":
    print(f"wrote {write()}")

"""``python -m hydrolab.derive``: regenerate the element kernels."""
from .codegen import write

if __name__ == "__main__":
    for path in write():
        print(f"wrote {path}")

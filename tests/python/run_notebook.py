"""Executes a Jupyter notebook with nbclient (Debian python3-nbclient, python3-ipykernel), in
the notebook's own folder, and fails on the first cell that raises. The notebook in git must
have its outputs stripped (no outputs, no execution counts): a notebook committed with outputs
fails too. Usage: run_notebook.py NOTEBOOK [TIMEOUT_SECONDS]"""
import os
import sys

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError


def stripped(notebook):
    """The code cells that carry outputs or an execution count (should be none in git)."""
    return [index for index, cell in enumerate(notebook.cells) if cell.cell_type == "code"
            and (cell.get("outputs") or cell.get("execution_count") is not None)]


def main(path, timeout):
    notebook = nbformat.read(path, as_version=4)
    dirty = stripped(notebook)
    if dirty:
        print(f"{path}: cells {dirty} carry outputs; strip them before committing")
        return 1
    client = NotebookClient(notebook, timeout=timeout, kernel_name="python3",
                            resources={"metadata": {"path": os.path.dirname(os.path.abspath(path))}})
    try:
        client.execute()
    except CellExecutionError as error:
        print(f"{path}: a cell raised:\n{error}")
        return 1
    images = sum(1 for cell in notebook.cells for output in cell.get("outputs", [])
                 if "image/png" in output.get("data", {}))
    for cell in notebook.cells:
        for output in cell.get("outputs", []):
            if output.get("output_type") == "stream" and output.get("name") == "stdout":
                sys.stdout.write(output["text"])
    print(f"{path}: {len(notebook.cells)} cells executed, {images} figures")
    return 0 if images > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 600))

"""Throughput table and JSON: ``python bench/throughput.py [--quick] [--json F] [--ppo]``.

The same as ``waveglider bench``; the code is ``waveglider.bench``.
"""

from waveglider.bench import main

if __name__ == "__main__":
    main()

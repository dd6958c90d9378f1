"""The junction networks and the tools that make them.

Each folder holds one junction: plain-XML sources (``<name>.nod.xml``, ``<name>.edg.xml``)
and the ``<name>.net.xml`` that ``python networks/build.py`` builds from them with
netconvert; ``python networks/author.py`` authors new junctions and checks any net.
"""

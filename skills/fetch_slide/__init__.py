"""Fetch Slide (Spiegel & Konidaris 2022, sec. 4.2): a Fetch arm strikes a puck toward a goal.

``env`` the MuJoCo env with a fixed puck start, ``dmp`` the movement primitive, ``skill`` the
strike policy and the parameterized skill, ``build`` how the shipped skill was made,
``labeller`` the simulated crowd worker, ``render`` the pictures, ``task`` the experiment's task.
"""

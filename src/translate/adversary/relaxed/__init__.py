"""The delete relaxation and the exact machinery: reachability, landmarks, hitting sets, interdiction."""

"""Social and interaction contracts: who enacts which role (thesis 3.3), and who plays which scene (3.4)."""

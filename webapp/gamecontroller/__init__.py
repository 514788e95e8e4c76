"""The field network: the GameController's packets in, approved coach messages out."""
